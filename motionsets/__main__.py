from motionsets.cli import main

raise SystemExit(main())
