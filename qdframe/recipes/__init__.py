"""From a YAML recipe to built components: the one path every recipe, stage and plan takes.

- :mod:`~qdframe.recipes.schema`: parameters checked against a component's signature.
- :mod:`~qdframe.recipes.recipe`: a recipe read, resolved against the registry, and hashed.
- :mod:`~qdframe.recipes.build`: the factory: a resolved recipe to task, algorithm and executor.
"""
