"""Shared by the Python scripts: one clear message instead of a traceback
when a module is missing. The scripts run with Debian's /usr/bin/python3,
which gets numpy, h5py and matplotlib from apt (scripts/setup.sh); another
python3 first on PATH (pyenv, a venv) may lack them."""
import importlib
import os
import sys

APT_PACKAGES = {"numpy": "python3-numpy", "h5py": "python3-h5py", "matplotlib": "python3-matplotlib"}


def import_or_exit(name):
    """The module `name`, or exit 2 naming the apt package that provides it
    (the status of the scripts' other usage errors, as argparse's)."""
    try:
        return importlib.import_module(name)
    except ImportError:
        script = os.path.basename(sys.argv[0])
        package = APT_PACKAGES.get(name, "python3-" + name)
        other = "" if sys.executable == "/usr/bin/python3" else ", or run the script with /usr/bin/python3"
        print(f"{script}: error: the Python module '{name}' is missing for {sys.executable}; "
              f"install it with 'sudo apt-get install {package}'{other}", file=sys.stderr)
        sys.exit(2)
