import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import os
import tempfile

# one hydrodynamic-coefficient cache for the whole test session (each distinct hull computed once),
# never the user's own cache
os.environ["COLLSIM_CACHE_DIR"] = tempfile.mkdtemp(prefix="collsim-test-cache-")
