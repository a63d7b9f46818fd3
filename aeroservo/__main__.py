"""``python -m aeroservo``: the command line."""

import sys

from .cli import main

status = main()
if status == 130:
    # Ctrl-C was handled (message printed, outputs removed).  A KeyboardInterrupt that
    # arrived inside code run from a source string (a dataclass being defined during a lazy
    # import) leaves CPython's "unhandled KeyboardInterrupt" flag set even though it was
    # caught, and under ``python -m`` the interpreter would then end by SIGINT (status -2)
    # instead of 130.  Any string evaluation resets that flag.
    exec("")  # noqa: S102
sys.exit(status)
