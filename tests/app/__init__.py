"""Tests of hdtorque.app."""
