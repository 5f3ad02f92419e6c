"""Tests of hdtorque.analysis."""
