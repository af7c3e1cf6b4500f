#!/usr/bin/env bash
# docs_links.sh (issue 21): every relative link of the documentation resolves. Reads README.md,
# docs/*.md, examples/README.md and validation/README.md; for each Markdown link or image
# [text](TARGET) outside fenced code blocks whose TARGET is not a URL (http:, https:, mailto:),
# the file or directory TARGET (relative to the document) must exist, and an anchor (#frag, alone
# or after a .md file) must be the GitHub anchor of a heading of that document: lower case, every
# character but letters, digits, blanks, '-' and '_' dropped, blanks made '-', repeated headings
# suffixed -1, -2, ... (non-ASCII characters are dropped on both sides before comparing).
# Prints one line per broken link (FILE:LINE: TARGET: what is wrong) and exits 1 if any.
# Usage: docs_links.sh SRCDIR
set -u
SRC=${1:-.}
cd "$SRC" || exit 2
fails=0
docs=(README.md docs/*.md examples/README.md validation/README.md)

# the anchors of a Markdown file, one a line
anchors() {
  awk '
    /^[ \t]*(```|~~~)/ { fence = !fence; next }
    fence { next }
    /^#+ / {
      h = $0; sub(/^#+ +/, "", h); sub(/ +#* *$/, "", h); h = tolower(h)
      gsub(/[^a-z0-9 _-]/, "", h); gsub(/ /, "-", h)
      if (h in seen) { seen[h]++; print h "-" seen[h] - 1 } else { seen[h] = 1; print h }
    }' "$1" | LC_ALL=C sed 's/[^ -~]//g'
}

for doc in "${docs[@]}"; do
  [ -f "$doc" ] || { echo "FAIL: $doc: missing" >&2; fails=$((fails + 1)); continue; }
  dir=$(dirname "$doc")
  # FILE LINE TARGET for every link outside code fences and inline code
  while IFS=$'\t' read -r line target; do
    case $target in
      http://* | https://* | mailto:*) continue ;;
    esac
    path=${target%%#*}
    frag=
    [ "$path" != "$target" ] && frag=${target#*#}
    if [ -z "$path" ]; then
      file=$doc
    else
      file=$dir/$path
      if [ ! -e "$file" ]; then
        echo "FAIL: $doc:$line: $target: no such file ($file)" >&2
        fails=$((fails + 1))
        continue
      fi
    fi
    if [ -n "$frag" ]; then
      case $file in
        *.md) ;;
        *) continue ;;
      esac
      want=$(printf '%s' "$frag" | LC_ALL=C sed 's/[^ -~]//g')
      if ! anchors "$file" | grep -qxF -- "$want"; then
        echo "FAIL: $doc:$line: $target: no heading with anchor #$frag in $file" >&2
        fails=$((fails + 1))
      fi
    fi
  done < <(awk '
    /^[ \t]*(```|~~~)/ { fence = !fence; next }
    fence { next }
    {
      s = $0; gsub(/`[^`]*`/, "", s)
      while (match(s, /\]\([^) \t]+\)/)) {
        printf "%d\t%s\n", NR, substr(s, RSTART + 2, RLENGTH - 3); s = substr(s, RSTART + RLENGTH)
      }
    }' "$doc")
done
if [ "$fails" -gt 0 ]; then
  echo "docs_links: $fails broken link(s)" >&2
  exit 1
fi
echo "docs_links: every relative link of ${docs[*]} resolves"
