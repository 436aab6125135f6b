import sys

from verification.framework import main

sys.exit(main(layer="validation"))
