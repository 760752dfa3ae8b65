#!/usr/bin/env bash
# Fails if code cites a file outside the repository (the shared reference folder or its sheets), or cites a
# section "docs/models.md §n", a verification case Vn or a quoted heading that docs/models.md does not have.
# Code: *.h, *.cc, *.py, *.sh, *.cmake and CMakeLists.txt files; git's files when <source-root> is a checkout
# (tracked and untracked, not ignored), else every file below it but build*/ and out/; tests/data/ is data.
# Usage: check_citations.sh <source-root>
set -euo pipefail
export LC_ALL=C.UTF-8
root=${1:?usage: check_citations.sh <source-root>}
cd "$root"

code_files() {
  if git rev-parse --show-toplevel >/dev/null 2>&1 && [[ $(git rev-parse --show-toplevel) == "$(pwd -P)" ]]; then
    git ls-files -z --cached --others --exclude-standard
  else
    find . \( -path ./.git -o -path './build*' -o -path ./out \) -prune -o -type f -print0 | sed -z 's|^\./||'
  fi | grep -zE '(\.(h|cc|py|sh|cmake)|(^|/)CMakeLists\.txt)$' | grep -zv '^tests/data/' || true
}
mapfile -d '' files < <(code_files)
if ((${#files[@]} == 0)); then
  echo "no code files found below $root" >&2
  exit 1
fi

status=0
report() {
  echo "$1" >&2
  status=1
}

# Patterns are written with [.] so that this script does not match itself.
outside='[.][.]/shared|(stack|design|reliability|book-ch2-5)[.]md|(?<!docs/)models[.]md'
while IFS= read -r hit; do
  report "citation outside the repository: ${hit}"
done < <(grep -HnP "$outside" "${files[@]}" || true)

models=docs/models.md
if [[ ! -f $models ]]; then
  report "docs/models.md missing: cannot check the cited sections"
  exit $status
fi
declare -A sections cases
while IFS= read -r number; do sections[$number]=1; done \
  < <(grep -oP '^#{1,4} §\K[0-9]+(\.[0-9]+)*' "$models" || true)
while IFS= read -r number; do cases[$number]=1; done < <(grep -oP '^\| V\K[0-9]+(?= \|)' "$models" || true)

# "docs/models.md §2.1, §8, V22": every § and V after the file name, in lists joined by , / – and "and".
citation='docs/models[.]md(?:(?:[ ,/]|–|and )*(?:§[0-9]+(?:[.][0-9]+)*(?:\([a-z]\))?|V[0-9]{1,2}\b))+'
while IFS=: read -r file line text; do
  while IFS= read -r number; do
    [[ -n ${sections[$number]:-} ]] || report "$file:$line: docs/models.md has no section §$number"
  done < <(grep -oP '§\K[0-9]+(\.[0-9]+)*' <<<"$text" || true)
done < <(grep -HnoP "$citation" "${files[@]}" || true)

# A bare V1…V22 in code is a verification case of docs/models.md §11.
while IFS=: read -r file line text; do
  while IFS= read -r number; do
    [[ -n ${cases[$number]:-} ]] || report "$file:$line: docs/models.md §11 has no verification case V$number"
  done < <(grep -oP '\bV\K[0-9]{1,2}\b' <<<"$text" || true)
done < <(grep -HnP '\bV[0-9]{1,2}\b' "${files[@]}" || true)

# docs/models.md "Capillary": some heading contains the quoted words.
while IFS=: read -r file line text; do
  heading=${text#*\"}
  heading=${heading%\"}
  grep -qF -- "$heading" < <(grep -E '^#{1,4} ' "$models") \
    || report "$file:$line: docs/models.md has no heading \"$heading\""
done < <(grep -HnoP 'docs/models[.]md,? "[^"]+"' "${files[@]}" || true)

if ((status == 0)); then echo "citations resolve inside the repository (${#files[@]} code files)"; fi
exit $status
