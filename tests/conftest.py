"""The test session's shared set-up."""

import atexit
import os
import shutil
import tempfile

# The compiled programs' disk cache (sptoc.fastpath.cache_dir) of this session in a temporary
# folder, not the user's ~/.cache; the CLI's subprocesses inherit it.
if "SPTOC_CACHE_DIR" not in os.environ:
    _cache = tempfile.mkdtemp(prefix="sptoc-test-cache-")
    os.environ["SPTOC_CACHE_DIR"] = _cache
    atexit.register(shutil.rmtree, _cache, True)
