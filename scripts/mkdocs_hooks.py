"""MkDocs hooks of the documentation site (mkdocs.yml, docs/site.md).

The pages are written to read on GitHub as they are: the top-level README.md links into
`docs/…`, the pages of docs/ link back to `../README.md`, and docs/README.md is the list of
pages. On the site:

- the top-level README.md is the home page (index.html), its `docs/` link prefix dropped;
- docs/README.md is the contents page (contents.html), since index.html is the home page;
- a page's link to `../README.md` goes to the home page;
- the Rust API reference that `cargo doc` wrote to target/doc/ is copied under rust/, so
  rust-api.md's links into it are files of the site (a missing one fails the strict build).

Only link prefixes are rewritten, never a link's target page or anchor: a broken link stays
broken and MkDocs's validation (strict) reports it.
"""

import os
import re

from mkdocs.structure.files import File

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# cargo doc's output: scripts/site.sh says where (cargo's target directory may be moved).
RUST_DOC = os.environ.get("GYRO_RIG_RUST_DOC", os.path.join(ROOT, "target", "doc"))

# A Markdown link or image target that starts with the given prefix: `](docs/…` or `](../README.md…`.
_TO_DOCS = re.compile(r"\]\(docs/")
_TO_README = re.compile(r"\]\(\.\./README\.md")


def on_files(files, config):
    # The home page: the top-level README, as a page of the site.
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        files.append(File.generated(config, "index.md", content=f.read()))
    # docs/README.md (which MkDocs would make index.html) becomes the contents page.
    contents = files.get_file_from_path("README.md")
    if contents is not None:
        contents.dest_uri = "contents.html"
    # The Rust API reference, as static files under rust/ (their links resolve by that path).
    if os.path.isdir(RUST_DOC):
        for dirpath, _, names in os.walk(RUST_DOC):
            for name in names:
                path = os.path.join(dirpath, name)
                uri = "rust/" + os.path.relpath(path, RUST_DOC).replace(os.sep, "/")
                # rustdoc's font licence in Markdown is copied as text, not made a page.
                if name.endswith(".md"):
                    uri += ".txt"
                files.append(File.generated(config, uri, abs_src_path=path))
    return files


def on_page_markdown(markdown, page, config, files):
    if page.file.src_uri == "index.md":
        markdown = _TO_DOCS.sub("](", markdown)
    return _TO_README.sub("](index.md", markdown)
