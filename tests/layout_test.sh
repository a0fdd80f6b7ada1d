#!/bin/bash
# analyze/'s three rooms hold one kind of thing each (README, "Layout"): the analyses neither
# print nor parse a command line (what the Python module calls must not write to the
# terminal or need Boost.Program_options), the formats do not print either, the analyses and
# formats include nothing of the commands, and no function in analyze/ is over 100 lines.
# Usage: layout_test.sh SOURCE_DIR
set -u
src=${1:?source directory}
fail=0
say() { echo "layout: $*"; fail=1; }

# What an analysis or a format must not use: the terminal, the command line, the reports' JSON.
for room in analyses formats; do
  hits=$(grep -nE 'std::(cout|cerr|clog)|[^a-z_]printf\(|fprintf|puts\(|<iostream>|program_options|nlohmann|"json\.hpp"|"options\.hpp"|exit\(' \
         "$src"/analyze/$room/*.{hpp,cpp} 2>/dev/null)
  [ -z "$hits" ] || say "analyze/$room/ prints or parses a command line:"$'\n'"$hits"
done
# Arrows run one way: commands -> formats -> analyses.
for header in "$src"/analyze/commands/*.hpp; do
  name=$(basename "$header")
  hits=$(grep -ln "#include \"$name\"" "$src"/analyze/analyses/* "$src"/analyze/formats/* 2>/dev/null)
  [ -z "$hits" ] || say "$hits include the command header $name"
done
for header in "$src"/analyze/formats/*.hpp; do
  name=$(basename "$header")
  hits=$(grep -ln "#include \"$name\"" "$src"/analyze/analyses/* 2>/dev/null)
  [ -z "$hits" ] || say "$hits include the format header $name"
done
# Every analyze/ source belongs to a room.
loose=$(find "$src/analyze" -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' \))
[ -z "$loose" ] || say "sources outside the three rooms: $loose"

# Function lengths, by Universal Ctags (the check is skipped where it is not installed).
if command -v ctags > /dev/null && ctags --version 2>/dev/null | grep -q Universal; then
  long=$(ctags --fields=+ne --kinds-c++=f -o - -R "$src/analyze" 2>/dev/null |
         awk -F'\t' '{ln = ""; en = ""; for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) ln = substr($i, 6); if ($i ~ /^end:/) en = substr($i, 5) }
                      if (en != "" && en - ln + 1 > 100) print $2 ": " $1 " has " en - ln + 1 " lines" }')
  [ -z "$long" ] || say "functions over 100 lines:"$'\n'"$long"
  # The check must see functions at all (a ctags that reads nothing would pass anything).
  count=$(ctags --fields=+ne --kinds-c++=f -o - -R "$src/analyze" 2>/dev/null | wc -l)
  [ "$count" -gt 100 ] || say "ctags found only $count functions in analyze/"
else
  echo "layout: Universal Ctags not installed: function lengths not checked"
fi
[ $fail = 0 ] && echo "layout: analyze/ in three rooms, arrows one way, no function over 100 lines"
exit $fail
