# A cosim sweep on a GitHub Actions matrix: each matrix job runs one shard of the grid
# (--shard I/N from the matrix's `shard` and `strategy.job-total`, so the list below is the one
# place that sets the count) and uploads its CSV; the merge job downloads every shard and runs
# sweep-merge (the first shard's critical.json comes along). Copy to
# .github/workflows/cosim-sweep.yml in the repository that holds your scenarios, and set
# COSIM_GIT_URL (a fork or a mirror of cosim) and COSIM_REF (the branch you pin); change the
# grid (--vary) and the `shard` list (0 to N-1) to yours.
name: cosim sweep
on: workflow_dispatch
env:
  COSIM_GIT_URL: "" # set me
  COSIM_REF: "main"
jobs:
  sweep:
    runs-on: ubuntu-latest
    strategy:
      matrix:
        shard: [0, 1, 2, 3]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/cosim
            ~/.cargo/registry
          key: cosim-${{ runner.os }}-${{ env.COSIM_REF }}
      - name: Install cosim (lean build, without the recording)
        run: command -v cosim || cargo install --locked --no-default-features --git "$COSIM_GIT_URL" --branch "$COSIM_REF" cosim
      - name: Run one shard of the grid
        run: cosim sweep scenarios/straight.toml --vary speed=0.2:0.8:0.2 --vary mu=0.3,0.4 --shard ${{ matrix.shard }}/${{ strategy.job-total }} --out out/sweep
      - uses: actions/upload-artifact@v4
        with:
          name: cosim-sweep-shard-${{ matrix.shard }}
          path: |
            out/sweep/sweep.shard-*.csv
            out/sweep/critical.json
  merge:
    needs: sweep
    runs-on: ubuntu-latest
    steps:
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/cosim
            ~/.cargo/registry
          key: cosim-${{ runner.os }}-${{ env.COSIM_REF }}
      - name: Install cosim (lean build, without the recording)
        run: command -v cosim || cargo install --locked --no-default-features --git "$COSIM_GIT_URL" --branch "$COSIM_REF" cosim
      - uses: actions/download-artifact@v4
        with:
          pattern: cosim-sweep-shard-*
          merge-multiple: true
          path: shards
      - name: Merge the shards
        run: cosim sweep-merge out/sweep shards/sweep.shard-*.csv
      - uses: actions/upload-artifact@v4
        with:
          name: cosim-sweep
          path: |
            out/sweep
            shards/critical.json
