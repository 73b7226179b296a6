from zenbots.cli import main

raise SystemExit(main())
