# Build the app and publish dist/ on GitHub Pages (docs/deploy.md, "GitHub Pages").
# The build is relative (vite.config.ts `base: "./"`), so a project site
# (https://USER.github.io/REPO/) and a user site work alike. In the repository's
# Settings > Pages, set Source to "GitHub Actions".
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# one deployment at a time; a newer push waits for the one in progress
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
      # scripts/lib/assets.mjs fetches Pyodide's numpy wheel with pip (checked against
      # pyodide-lock.json's sha256)
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      # npm ci, Pyodide's core, the numpy wheel, pysim.zip, type-check, vite build -> dist/
      - run: npm run build
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
