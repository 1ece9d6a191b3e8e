#!/usr/bin/env python3
"""Write the course edition's configuration: _config.yml with every exercise solution hidden.

Usage: python tools/student_config.py OUT.yml        (make student does this)
"""
import sys
from pathlib import Path

import yaml


def student(config):
    config = dict(config)
    config["title"] = f"{config['title']} (course edition)"
    sphinx = dict(config.get("sphinx", {}))
    sphinx["config"] = dict(sphinx.get("config", {}), hide_solutions=True)
    config["sphinx"] = sphinx
    return config


if __name__ == "__main__":
    base = yaml.safe_load(Path("_config.yml").read_text(encoding="utf-8"))
    Path(sys.argv[1]).write_text(yaml.safe_dump(student(base), sort_keys=False), encoding="utf-8")
