from aim65.cli import main

raise SystemExit(main())
