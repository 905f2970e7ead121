"""``python -m motionsets.bench`` runs the leaderboard (same options as ``python -m motionsets.bench.leaderboard``)."""

import sys

from motionsets.bench.leaderboard import main

sys.exit(main())
