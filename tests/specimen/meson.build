# tests of specimen
