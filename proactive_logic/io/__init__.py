"""Readers and writers of the files proactive-logic exchanges."""
