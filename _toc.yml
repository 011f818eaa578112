format: jb-book
root: book/intro
chapters:
  - file: notebooks/01_sources
  - file: notebooks/02_detectors
  - file: notebooks/03_noise
  - file: notebooks/reproduction
  - file: book/errata
  - file: book/references
