# cosim's verdicts in a GitLab CI pipeline: include this job in the .gitlab-ci.yml of the
# repository that holds your `scenarios/`, and set COSIM_GIT_URL (a fork or a mirror of cosim)
# and COSIM_REF (the branch or tag you pin). The job fails on exit 1 (a gate diverged, or a slip
# the scenario does not declare) and exit 2 (bad input); junit.xml feeds GitLab's test report,
# and out/cosim-summary.md (a Markdown table) can be posted to the merge request. The verdict
# cache (.cosim-cache) is kept between jobs: a scenario none of whose files changed (scenario,
# robot, meshes, plans, load-cell data), checked by the same cosim binary with the same options,
# is not run again (its row says "cached").
cosim:
  image: rust:latest
  variables:
    COSIM_GIT_URL: "" # set me
    COSIM_REF: "main"
    CARGO_HOME: "$CI_PROJECT_DIR/.cargo"
  cache:
    key: "cosim-$COSIM_REF"
    paths:
      - .cargo/bin/cosim
      - .cargo/registry
      - .cosim-cache
  script:
    - export PATH="$CARGO_HOME/bin:$PATH"
    - command -v cosim || cargo install --locked --no-default-features --git "$COSIM_GIT_URL" --branch "$COSIM_REF" cosim
    - cosim check scenarios --out out/cosim --cache .cosim-cache --summary-md out/cosim-summary.md
  artifacts:
    when: always
    paths:
      - out/cosim
      - out/cosim-summary.md
    reports:
      junit: out/cosim/junit.xml
