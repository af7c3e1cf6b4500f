"""run_pytest.py: runs the binding's tests (tests/python) with pytest, or skips them (exit 77,
ctest's SKIP_RETURN_CODE) with a message when pytest, cffi or numpy is missing."""
import os
import sys

for mod, pkg in (("pytest", "python3-pytest"), ("cffi", "python3-cffi"), ("numpy", "python3-numpy")):
    try:
        __import__(mod)
    except ImportError:
        print("SKIPPED: the Python binding's tests need %s (%s; .ci/deps.sh installs it), "
              "not found for %s" % (mod, pkg, sys.executable))
        sys.exit(77)
import pytest  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", here] + sys.argv[1:]))
