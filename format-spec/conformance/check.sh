#!/usr/bin/env bash
# Decodes every conformance vector and compares with valid.tsv / invalid.tsv.
# Usage: format-spec/conformance/check.sh MESHWAVE
set -euo pipefail
mw="$1"
here="$(cd "$(dirname "$0")" && pwd)"
fail=0
while IFS=$'\t' read -r name stream opts frames vertices triangles ph th ah fh; do
  [[ "$name" == \#* ]] && continue
  o=(); [ "$opts" != "-" ] && read -r -a o <<< "$opts"
  j=$("$mw" decode "$here/valid/$stream.mwv" "${o[@]}" --json)
  got=$(/usr/bin/python3 -c 'import json,sys; j=json.loads(sys.argv[1]); print("\t".join([str(j["frames"]), str(j["vertices"]), str(j["triangles"]), j["positions_fnv1a64"], j["triangles_fnv1a64"], j["attributes_fnv1a64"], j["faces_fnv1a64"]]))' "$j")
  want=$(echo -e "$frames\t$vertices\t$triangles\t$ph\t$th\t$ah\t$fh")
  if [ "$got" != "$want" ]; then echo "FAIL $name: got $got, want $want"; fail=1; else echo "ok   $name"; fi
done < "$here/valid.tsv"
while IFS=$'\t' read -r name text opts; do
  [[ "$name" == \#* ]] && continue
  o=(); [ -n "${opts:-}" ] && read -r -a o <<< "$opts"
  if err=$("$mw" decode "$here/invalid/$name.mwv" "${o[@]}" 2>&1 >/dev/null); then
    echo "FAIL $name: decoded, must fail"; fail=1
  elif [[ "$err" != *"$text"* ]]; then
    echo "FAIL $name: error '$err' lacks '$text'"; fail=1
  else
    echo "ok   $name (fails: $text)"
  fi
done < "$here/invalid.tsv"
exit $fail
