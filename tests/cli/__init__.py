"""Tests of hdtorque.cli."""
