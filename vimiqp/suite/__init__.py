"""The generated benchmark suite (issue #17): seeded task classes written as scenario files.

``vimiqp.suite.generate.generate_suite(seed, per_class)`` is the pure entry point (see its
module docstring for the classes and why each task has a solution); ``shapes`` holds the
object outlines and their resting facets; ``writer`` turns tasks into scenario YAML.
"""
