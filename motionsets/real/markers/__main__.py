"""``python -m motionsets.real.markers check|geometry``: see :mod:`motionsets.real.markers.cli`."""

from motionsets.real.markers.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
