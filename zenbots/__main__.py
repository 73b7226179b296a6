# the package's __init__ has taken the working directory off the path (see there)
from zenbots.cli import entry

entry()
