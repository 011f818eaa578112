format: jb-book
root: book/intro
parts:
  - caption: Chapters
    numbered: true
    chapters:
      - file: notebooks/01_sources
      - file: notebooks/02_detectors
      - file: notebooks/03_noise
      - file: notebooks/04_principles
      - file: notebooks/05_azimuth_elevation
      - file: notebooks/06_limits
      - file: notebooks/07_explorer
      - file: notebooks/08_orbit
  - caption: Reference
    chapters:
      - file: notebooks/reproduction
      - file: book/errata
      - file: book/references
      - file: book/glossary
      - file: book/run
      - file: book/teaching
