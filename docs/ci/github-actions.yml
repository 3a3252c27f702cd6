# cosim's verdicts in a robotics team's GitHub Actions CI: copy to .github/workflows/cosim.yml in
# the repository that holds your `scenarios/` (and the URDFs they name), and set COSIM_GIT_URL
# to where you get cosim from (a fork or a mirror) and COSIM_REF to the branch you pin.
# The lean build (no recording) takes a few minutes once; the cache keeps the binary after that.
# The job fails on exit 1 (a gate diverged, or a slip the scenario does not declare) and exit 2
# (bad input); the verdicts table is appended to the job summary, and junit.xml and check.json
# are kept as artifacts either way. The verdict cache (.cosim-cache) is kept between jobs: a
# scenario none of whose files changed (scenario, robot, meshes, plans, load-cell data), checked
# by the same cosim binary with the same options, is not run again (its row says "cached").
# actions/cache never overwrites a key, so each run saves under its commit and restores the
# newest earlier one.
name: cosim check
on: [push, pull_request]
env:
  COSIM_GIT_URL: "" # set me
  COSIM_REF: "main"
jobs:
  cosim:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/cosim
            ~/.cargo/registry
          key: cosim-${{ runner.os }}-${{ env.COSIM_REF }}
      - uses: actions/cache@v4
        with:
          path: .cosim-cache
          key: cosim-verdicts-${{ runner.os }}-${{ github.sha }}
          restore-keys: cosim-verdicts-${{ runner.os }}-
      - name: Install cosim (lean build, without the recording)
        run: command -v cosim || cargo install --locked --no-default-features --git "$COSIM_GIT_URL" --branch "$COSIM_REF" cosim
      - name: Check the scenarios (the verdicts table goes to the job summary)
        run: cosim check scenarios --out out/cosim --cache .cosim-cache --summary-md "$GITHUB_STEP_SUMMARY"
      - name: Keep the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: cosim-reports
          path: out/cosim
