"""The student's code on top of the engine: compiled and run (load.py), as a drive
(drive.py) or as evolution's fitness (fitness.py), and the starters the page shows."""
