#!/usr/bin/python3
import sys
from tetflow.cli import main
sys.exit(main())
