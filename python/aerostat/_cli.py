"""The ``aerostat`` console script: replaces this process with the Rust ``aerostat`` binary
shipped in the wheel, so the command behaves exactly as the CLI (arguments, output, signals,
exit codes), and ``aerostat study run --dask`` finds itself (its workers run the same binary)."""

import os
import sys


def main():
    from aerostat import binary

    try:
        exe = binary()
    except FileNotFoundError as e:
        print(f"aerostat: error: {e}", file=sys.stderr)
        return 1
    env = dict(os.environ)
    # The Dask driver starts `python -m aerostat.study_bridge`: with this Python and this package.
    env.setdefault("AEROSTAT_PYTHON", sys.executable)
    env.setdefault("AEROSTAT_PYTHONPATH", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    os.execve(exe, [exe, *sys.argv[1:]], env)


if __name__ == "__main__":
    sys.exit(main())
