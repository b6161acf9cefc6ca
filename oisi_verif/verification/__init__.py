"""Verification layer: requirements, scenario spaces, metrics, margins, campaigns, the gate.

It reaches the models only through scenario files and the unit registry.
"""
