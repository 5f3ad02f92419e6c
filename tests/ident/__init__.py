"""Tests of hdtorque.ident."""
