"""The tether as a line: materials, stiffness and line dynamics; the built end stops' laws (end_stops).
"""
