# The README's main job on every push and pull request: set up a fresh Debian 12
# machine, prove generated/ is what hlsl/ compiles to, render every scene on
# OpenGL (OSMesa), Vulkan (lavapipe) and the NumPy reference, and publish the
# report (build/report: index.html, report.json, junit.xml).
name: shaders

on:
  push:
  pull_request:

permissions:
  contents: read
  checks: write  # the JUnit check run

concurrency:
  group: shaders-${{ github.ref }}
  cancel-in-progress: true

jobs:
  shaders:
    name: check and validate
    runs-on: ubuntu-latest
    container: debian:12  # what .ci/setup and the README assume
    timeout-minutes: 30
    steps:
      - uses: actions/checkout@v4

      - name: Set up (Debian packages, .venv)
        run: bash .ci/setup

      - name: generated/ is up to date with hlsl/
        run: .venv/bin/lantern check --format github

      - name: Render the scenes (gl, vk, reference)
        run: .venv/bin/lantern validate --format github --report build/report

      - name: Upload the validation report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: validation-report
          path: build/report/
          if-no-files-found: warn

      - name: Publish the JUnit results
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: build/report/junit.xml
          check_name: lantern validate

  tests:
    name: tests (ruff, mypy, pytest)
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 30
    steps:
      - uses: actions/checkout@v4

      - name: Set up (Debian packages, .venv)
        run: bash .ci/setup

      - name: Lint, types and tests
        run: bash .ci/test
