# Equivalent mutants of the run machinery (benchmarks/mutation.py): key 'file | function | change', value: why.
? qdframe/interrupts.py | install | _requested = False  ->  _requested = None
: 'the flag is only read by ``if _requested``: None is as false as False'
? qdframe/interrupts.py | check | _requested = False  ->  _requested = None
: 'the flag is only read by ``if _requested``: None is as false as False'
