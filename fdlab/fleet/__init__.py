"""(namespace added below)"""
