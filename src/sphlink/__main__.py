from sphlink.cli import main

main()
