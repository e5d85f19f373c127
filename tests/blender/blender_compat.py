# Shims that let Debian's Blender 3.4 add-ons run on Debian 12's Python 3.11 and NumPy 1.24.
# Import this module before calling an importer or exporter (the scripts of this folder put
# their own folder on sys.path first). Neither shim changes what the add-ons compute.
# - open(): the BVH importer opens files with mode "rU"; Python 3.11 removed "U".
# - numpy.bool: removed in NumPy 1.24; the glTF importer (and some FBX add-on paths) still use it.
import builtins

import numpy

_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _open(file, mode, *args, **kwargs)


builtins.open = _open_without_u
if not hasattr(numpy, "bool"):
    numpy.bool = bool
