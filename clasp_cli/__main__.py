from clasp_cli.cli import main

main()
