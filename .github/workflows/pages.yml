# Publish the book: on every push to main, build it (every notebook executed, any warning fatal) and
# deploy _build/html to GitHub Pages. Enable once: Settings -> Pages -> Source: "GitHub Actions".
name: Publish the book

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One deployment at a time; a run already deploying is allowed to finish.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
          cache: pip
          cache-dependency-path: pyproject.toml
      - uses: actions/setup-node@v4  # npm installs the book's own MathJax (Makefile)
        with:
          node-version: "20"
      - name: Build the book
        run: make book
      - name: Print the book to PDF, published beside the HTML (_build/html/pilsencube-book.pdf)
        run: sudo apt-get install -y poppler-utils chromium-browser || true; make pdf
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _build/html

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
