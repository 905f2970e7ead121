from generators.reaching import main

raise SystemExit(main())
