"""The reproduction layer: Section IV of the paper regenerated from the layers below.

- :mod:`.runs`: what runs (the paper's cases, Table 8), under typed run keys;
- :mod:`.variants`: the register's alternatives (readings, and vehicles built from the parsed
  vehicle);
- :mod:`.optima`: the optimum of each Table 8 case and of Sec. IV-A (``sptoc.verify``);
- :mod:`.montecarlo`: beyond the paper, the Monte-Carlo study and its figures;
- :mod:`.claims`: the paper's claims, measured;
- :mod:`.records`: the typed records and their serialisation (``results.json``);
- :mod:`.collect`: the run's results into one :class:`~.records.Report`;
- :mod:`.markdown`: ``report.md``; :mod:`.readme`: the README's generated block;
- :mod:`.figures`: the figure plan; :mod:`.drawing`: the drawing (the only matplotlib user);
- :mod:`.reproduce`: the whole job.
"""
