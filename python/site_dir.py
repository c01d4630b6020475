"""Prints where a Python package goes under an install prefix (argv[1]),
relative to it: this interpreter's own site directory under the prefix if it
has one (Debian's python3 and /usr/local: lib/python3.11/dist-packages),
else the standard lib/pythonX.Y/site-packages. Used by python/CMakeLists.txt."""
import os
import sys
import sysconfig

prefix = os.path.realpath(sys.argv[1])
found = []
for entry in sys.path:
    if os.path.basename(entry) not in ("site-packages", "dist-packages"):
        continue
    path = os.path.realpath(entry)
    if path.startswith(prefix + os.sep):
        relative = os.path.relpath(path, prefix)
        # /usr also holds /usr/local/...: take the prefix's own lib folder.
        if relative.split(os.sep)[0].startswith("lib"):
            found.append(relative)
if not found:
    path = sysconfig.get_path("platlib", "posix_prefix",
                              vars={"base": prefix, "platbase": prefix})
    found.append(os.path.relpath(path, prefix))
print(found[0])
