import sys

from cases.framework import main

sys.exit(main(layer="validation"))
