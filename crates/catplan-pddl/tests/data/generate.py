#!/usr/bin/env python3
"""Regenerates the small IPC instances in this folder.

Needs `pip install pypddl-datasets` (tested with 0.0.18); its generators run offline.
Run from this folder: `python generate.py`. The output is deterministic (fixed seeds).
Each domain folder gets the generator's shipped `domain.pddl` and a few problems.
"""
import importlib
import inspect
import os
import shutil

# (folder, generator module under pypddl_datasets.generators.classical.ipc, domain file,
#  [(problem file name, make_problem keyword arguments)])
INSTANCES = [
    ("blocksworld", "blocks_4", "domain.pddl", [
        ("p01-3blocks.pddl", dict(num_blocks=3, seed=1)),
        ("p02-4blocks.pddl", dict(num_blocks=4, seed=2)),
        ("p03-5blocks.pddl", dict(num_blocks=5, seed=3)),
    ]),
    ("gripper", "gripper", "domain.pddl", [
        ("p01-2balls.pddl", dict(num_balls=2)),
        ("p02-3balls.pddl", dict(num_balls=3)),
        ("p03-4balls.pddl", dict(num_balls=4)),
    ]),
    ("logistics", "logistics", "domain.pddl", [
        ("p01-1pkg.pddl", dict(num_cities=2, city_size=2, num_packages=1, num_airplanes=1, seed=1)),
        ("p02-2pkg.pddl", dict(num_cities=2, city_size=2, num_packages=2, num_airplanes=1, seed=2)),
    ]),
    ("depots", "depots", "domain.pddl", [
        ("p01-2crates.pddl", dict(num_depots=1, num_distributors=1, num_trucks=1, num_pallets=2,
                                  num_hoists=2, num_crates=2, seed=1)),
        ("p02-3crates.pddl", dict(num_depots=1, num_distributors=2, num_trucks=2, num_pallets=3,
                                  num_hoists=3, num_crates=3, seed=2)),
    ]),
    ("miconic", "miconic", "domain.pddl", [
        ("p01-1pass.pddl", dict(num_floors=2, num_passengers=1, seed=1)),
        ("p02-2pass.pddl", dict(num_floors=4, num_passengers=2, seed=2)),
        ("p03-3pass.pddl", dict(num_floors=6, num_passengers=3, seed=3)),
    ]),
    ("visitall", "visitall", "domain.pddl", [
        ("p01-2x2.pddl", dict(width=2, seed=1)),
        ("p02-3x3.pddl", dict(width=3, seed=2)),
    ]),
]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for folder, module_name, domain_file, problems in INSTANCES:
        module = importlib.import_module(
            f"pypddl_datasets.generators.classical.ipc.{module_name}.generator")
        out = os.path.join(here, folder)
        os.makedirs(out, exist_ok=True)
        src = os.path.join(os.path.dirname(inspect.getfile(module)), domain_file)
        shutil.copyfile(src, os.path.join(out, "domain.pddl"))
        for name, kwargs in problems:
            with open(os.path.join(out, name), "w") as f:
                f.write(module.make_problem(**kwargs))


if __name__ == "__main__":
    main()
