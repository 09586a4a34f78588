#!/usr/bin/env bash
# tools/check_doc_links passes on this tree, and fails, naming the file, the line and the
# target, on a copy of its Markdown with a broken link added: a relative path that does not
# exist, and an image in docs/ whose file is gone.
#   doc_links_test.sh SOURCE_DIR
set -euo pipefail
src="$(cd "$1" && pwd)"
python3 "$src/tools/check_doc_links" "$src"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
copy_tree() {  # the tree as symbolic links (cp -s), so the copy costs no file contents
  rm -rf "$work/tree"
  mkdir "$work/tree"
  for entry in "$src"/* "$src"/.[!.]*; do
    case "$(basename "$entry")" in build* | .git | out | data*) continue ;; esac  # outputs
    if [ -e "$entry" ]; then cp -rs "$entry" "$work/tree/"; fi
  done
}
check_caught() {  # FILE LINE_TEXT TARGET
  copy_tree
  rm -f "$work/tree/$1"
  cp "$src/$1" "$work/tree/$1"
  printf '\n%s\n' "$2" >> "$work/tree/$1"
  if python3 "$src/tools/check_doc_links" "$work/tree" > "$work/out.txt"; then
    echo "doc_links_test: $3 in $1 was not caught" >&2
    exit 1
  fi
  cat "$work/out.txt"
  grep -q "^$1:[0-9]*: broken link $3$" "$work/out.txt" || { echo "doc_links_test: wrong report" >&2; exit 1; }
  [ "$(wc -l < "$work/out.txt")" -eq 1 ] || { echo "doc_links_test: more than one report" >&2; exit 1; }
}
check_caught README.md "See [the design](docs/no_such_page.md#stages)." "docs/no_such_page.md#stages"
check_caught docs/exploration.md "![map](../docs/missing_picture.png)" "../docs/missing_picture.png"
echo "doc_links_test: each broken link was caught"
