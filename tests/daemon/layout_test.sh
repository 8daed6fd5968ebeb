#!/bin/bash
# The daemon's layout rules, checked on the source tree:
#   - each folder of daemon/ includes only itself and the folders below it
#     (rt < sources < services < runtime < cli), and has a README.md saying what lives there;
#   - no file in daemon/ is over 300 lines;
#   - no function over 80 lines: from its first line at column 0 (outside any body) to the brace
#     that closes it, braces in strings and comments not counted. Members defined inside a class
#     body are counted with the class, which is not held to the limit (none is near it).
# Usage: layout_test.sh SOURCE_DIR
set -u
src=${1:?source dir}
cd "$src/daemon" || exit 2
order=(rt sources services runtime cli)
rank() { local i; for i in "${!order[@]}"; do [ "${order[$i]}" = "$1" ] && { echo "$i"; return; }; done; echo -1; }
fail=0
for dir in "${order[@]}"; do
  [ -f "$dir/README.md" ] || { echo "daemon/$dir has no README.md"; fail=1; }
done
for f in */*.cpp */*.hpp; do
  dir=${f%%/*}
  r=$(rank "$dir")
  [ "$r" -ge 0 ] || { echo "daemon/$f: folder $dir is not in the layering (${order[*]})"; fail=1; continue; }
  while read -r inc; do
    idir=${inc%%/*}
    ir=$(rank "$idir")
    if [ "$ir" -lt 0 ] || [ "$ir" -gt "$r" ]; then
      echo "daemon/$f includes daemon/$inc: $dir may include only ${order[*]:0:$((r + 1))}"
      fail=1
    fi
  done < <(sed -n 's|^#include "daemon/\([^"]*\)".*|\1|p' "$f")
  n=$(wc -l < "$f")
  [ "$n" -le 300 ] || { echo "daemon/$f: $n lines (at most 300)"; fail=1; }
  awk -v file="daemon/$f" '
    { line = $0; gsub(/"([^"\\]|\\.)*"/, "\"\"", line); gsub(/'"'"'([^'"'"'\\]|\\.)*'"'"'/, "0", line); sub(/\/\/.*/, "", line) }
    depth == 0 && /^(namespace|extern)/ { next }            # a namespace is not a body
    depth == 0 && /^}/ { next }                             # its end
    depth == 0 && !start && /^[A-Za-z]/ && line !~ /^(using|typedef|#)/ { start = NR; head = $0 }
    {
      opens = gsub(/\{/, "{", line); closes = gsub(/\}/, "}", line)
      depth += opens - closes
      if (start && depth == 0 && (opens || closes)) {
        len = NR - start + 1
        if (len > 80 && head !~ /^(class|struct|enum|union)/) { printf "%s:%d: function of %d lines (at most 80): %s\n", file, start, len, head; bad = 1 }
        start = 0
      } else if (start && depth == 0 && line ~ /;[[:space:]]*$/) start = 0   # a declaration
    }
    END { exit bad }' "$f" || fail=1
done
[ "$fail" = 0 ] && echo "daemon/ layout: ${order[*]}; every file ≤ 300 lines, every function ≤ 80 lines"
exit "$fail"
