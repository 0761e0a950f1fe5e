"""Simulation of one record: the typed record spec and its key, the Cummins time domain (compiled
RK4, force laws, turning-point tracker, event location), control, drift, the frequency-domain
check, the reducers run in the workers and a record's warnings (record_warnings).
"""
