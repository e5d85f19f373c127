#!/usr/bin/env bash
# Fills a libFuzzer corpus folder with small real and malformed inputs for one fuzzer.
# Usage: seed_corpus.sh FUZZER CORPUS_DIR DATA_DIR
set -euo pipefail
fuzzer="$1" corpus="$2" data="$3"
here="$(cd "$(dirname "$0")" && pwd)"
fixtures="$here/../fixtures"
copy() { for f in "$@"; do [ -f "$f" ] && cp "$f" "$corpus/" || true; done; }
case "$fuzzer" in
  fuzz_bvh)
    copy "$data"/perform-effort/Picking_0_0_0_0.bvh "$data"/perform-effort/throwing_1_0_1_1.bvh
    copy "$fixtures"/bvh/* ;;
  fuzz_asf_amc)
    # The fuzzer splits its input at the first NUL byte: ASF text, NUL, AMC text.
    if [ -f "$data/hdm05/HDM_dg.asf" ]; then
      { cat "$data/hdm05/HDM_dg.asf"; printf '\0'; head -c 60000 "$data/hdm05/HDM_dg_06-03_03_120.amc"; } \
        > "$corpus/hdm05_seed"
    fi
    for f in "$fixtures"/asf/*.asf; do
      [ -f "$f" ] || continue
      amc="${f%.asf}.amc"
      [ -f "$amc" ] && { cat "$f"; printf '\0'; cat "$amc"; } > "$corpus/$(basename "$f").seed"
    done ;;
  fuzz_c3d)
    # fixtures/c3d: the synthetic Intel/DEC/MIPS takes and the vendor_* files whose header and
    # parameters disagree with their data (written by tests/authoring/io/c3d_vendor_test.cpp).
    copy "$data"/hdm05/HDM_dg_06-03_03_120.c3d "$fixtures"/c3d/* ;;
  fuzz_gltf)
    copy "$fixtures"/gltf/* ;;
  fuzz_fbx)
    copy "$fixtures"/fbx/*.fbx ;;
  *) ;;
esac
