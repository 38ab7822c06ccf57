# Render every scenario on each push and pull request, keep the images as artifacts, and on
# a pull request compare them with the main branch's latest render.
#
# To use it in your own repository, copy this file to .github/workflows/render.yml; the
# scenarios are read from `scenarios/`. tests/it/workflow.rs runs these steps locally.
name: render

on:
  push:
    branches: [main]
  pull_request:

permissions:
  contents: read
  actions: read

jobs:
  render:
    name: render ${{ matrix.shard }}
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        shard: ["1/2", "2/2"]
    steps:
      - uses: actions/checkout@v4
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
          restore-keys: cargo-${{ runner.os }}-
      - name: Build
        run: cargo build --release --locked
      - name: Render
        run: >-
          target/release/armsim render scenarios --out out --quiet
          --shard "${{ matrix.shard }}" --markdown "$GITHUB_STEP_SUMMARY"
      - name: Name the artifact
        if: always()
        run: |
          shard='${{ matrix.shard }}'
          echo "ARTIFACT=images-${shard/\//-of-}" >> "$GITHUB_ENV"
      - name: Upload the images
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: ${{ env.ARTIFACT }}
          path: out/

  diff:
    name: compare with main
    needs: render
    if: github.event_name == 'pull_request'
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
          restore-keys: cargo-${{ runner.os }}-
      - name: Build
        run: cargo build --release --locked
      - name: Download this run's images
        uses: actions/download-artifact@v4
        with:
          pattern: images-*
          merge-multiple: true
          path: new
      - name: One gallery for all shards
        run: target/release/armsim gallery new
      - name: Download main's latest images
        env:
          GH_TOKEN: ${{ github.token }}
        run: |
          run=$(gh run list --repo "$GITHUB_REPOSITORY" --workflow render.yml --branch main \
            --event push --status success --limit 1 --json databaseId --jq '.[0].databaseId')
          if [ -z "$run" ]; then
            echo "No successful render on main yet: nothing to compare with." >> "$GITHUB_STEP_SUMMARY"
            exit 0
          fi
          gh run download "$run" --repo "$GITHUB_REPOSITORY" --pattern 'images-*' --dir baseline-shards
          mkdir -p baseline
          for shard in baseline-shards/*/; do cp -R "$shard". baseline/; done
          echo "BASELINE=baseline" >> "$GITHUB_ENV"
      - name: Compare
        if: env.BASELINE != ''
        run: >-
          target/release/armsim diff baseline new --report report
          --markdown "$GITHUB_STEP_SUMMARY"
      - name: Upload the report and the gallery
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: diff-report
          path: |
            report/
            new/
