"""The engine: the model and its parameters, the fish, the physics, the network and
drives, the fitness terms, the gene layout (a genome decoded into fish and network) and
the rollout that simulates and scores them. Imports only pysim.errors below it."""
