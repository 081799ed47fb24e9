# The documentation site: docs/ built by MkDocs (`scripts/site.sh`, also run by ./test.sh) into
# target/site/. Why MkDocs and what the build checks: docs/site.md.
site_name: gyro-rig
site_description: A MuJoCo test rig for gyroscopic instruments on a moving deck
docs_dir: docs
site_dir: target/site
# Pages as files (contents.html, not contents/), so that the built site also opens from disk.
use_directory_urls: false
strict: true
# scripts/mkdocs_hooks.py: the top-level README.md as the home page, docs/README.md as the
# contents, and the Rust API reference (cargo doc's target/doc) under rust/ (rust-api.md links it).
hooks:
  - scripts/mkdocs_hooks.py
theme:
  name: material
  # The system's fonts: the site loads nothing from outside itself (no web-font service).
  font: false
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - content.code.copy
plugins:
  # Search runs in a web worker, which a browser starts only for a page served over HTTP
  # (docs/site.md); the pages and their navigation work from disk too.
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # gyro_rig from its sources: the Python modules and the extension's stubs
          # (_native.pyi), so the reference needs no built extension.
          paths: [python]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_symbol_type_heading: true
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
# Every warning is an error (strict): a link to a missing page or anchor, a page left out of
# the nav, an absolute link, a link to a file outside the site.
validation:
  omitted_files: warn
  not_found: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - tables
  - attr_list
  - md_in_html
  - toc:
      permalink: true
      # Anchors as GitHub makes them (lower case, punctuation dropped, each space a hyphen),
      # so that one `page.md#anchor` works on GitHub and on the site.
      slugify: !!python/object/apply:pymdownx.slugs.slugify
        kwds:
          case: lower
  - pymdownx.superfences
  - pymdownx.highlight:
      use_pygments: true
nav:
  - Home: index.md
  - Contents: README.md
  - Getting started:
      - install.md
      - usage.md
      - recording.md
  - Reference:
      - conventions.md
      - scenario.md
      - cli.md
      - export.md
      - model.md
      - instruments.md
      - programme.md
      - python.md
  - Controllers and instruments:
      - laws.md
      - lockstep.md
      - fmu.md
      - gyrocompass.md
      - vertical-gyro.md
  - Physics and results:
      - physics.md
      - results.md
      - seas.md
      - turns.md
      - sweeps.md
  - Guarantees, speed and code:
      - trust.md
      - speed.md
      - tests.md
      - code.md
      - site.md
  - API reference:
      - Python: python-api.md
      - Rust: rust-api.md
