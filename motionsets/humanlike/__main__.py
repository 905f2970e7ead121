from motionsets.humanlike.cli import main

raise SystemExit(main())
