from motionsets.real.ue_adl.cli import main

raise SystemExit(main())
