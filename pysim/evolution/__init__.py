"""Evolution on top of the engine and the student's code: the optimisers (optim/), one
run (run.py: ask, evaluate, tell, checkpoint) and a process pool for its evaluations."""
