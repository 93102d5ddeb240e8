#!/usr/bin/env python3
"""A UW-CSE-like department (issue "inference users can trust": Tuffy's `cse`, built alike).

Tuffy's `cse` sample is not in the corpus. The issue gives its size (4,624 query atoms = 68 x 68
advisedBy atoms, 357,286 ground features), which is the university program of Tuffy's samples/univ
over 68 people plus an at-most-one-advisor rule (68^3 groundings). This writes such a program and a
department of N people drawn from a seed: professors with positions, students in phases, advisors,
and papers that advisors and their students wrote together (plus papers of one author).

    gen_cse.py N SEED OUT.mln OUT.db

Query: advisedBy, professor, student (the program's open predicates). Deterministic per seed.
"""
import random
import sys

PROGRAM = """// UW-CSE-like program: Tuffy samples/univ/univ_prog.mln's clauses, with weights of the size a
// learner gives them (near-deterministic type rules), and an at-most-one-advisor rule.
professor(person)
student(person)
advisedBy(person, person)
*publication(title, person)
*inPhase(person, phase)
*hasPosition(person, position)

6 professor(a1) v student(a1)
6 !professor(a1) v !student(a1)
4 student(a1) v !advisedBy(a1,a2)
4 professor(a1) v !advisedBy(a2,a1)
3 student(a1) v !inPhase(a1,PreQuals)
3 student(a1) v !inPhase(a1,PostQuals)
3 professor(a1) v !hasPosition(a1,Faculty)
3 professor(a1) v !hasPosition(a1,Facultyemeritus)
1.5 !professor(a2) v !student(a1) v advisedBy(a1,a2) v !publication(a3,a1) v !publication(a3,a2) v a1 = a2
0.5 !advisedBy(a1,a2) v inPhase(a1,PreQuals) v !hasPosition(a2,Faculty)
0.5 !advisedBy(a1,a2) v inPhase(a1,PostQuals) v !hasPosition(a2,Faculty)
2 !advisedBy(a1,a2) v !advisedBy(a1,a3) v a2 = a3
-0.5 professor(a1)
-0.5 student(a1)
-3 advisedBy(a1,a2)
"""


def main(argv):
    if len(argv) != 5:
        sys.stderr.write(__doc__)
        return 2
    n, seed, mln_path, db_path = int(argv[1]), int(argv[2]), argv[3], argv[4]
    rng = random.Random(seed)
    people = [f"P{i}" for i in range(n)]
    n_prof = max(1, n // 4)
    profs, students = people[:n_prof], people[n_prof:]
    lines = []
    for p in profs:
        if rng.random() < 0.9:
            lines.append(f"hasPosition({p},{'Faculty' if rng.random() < 0.8 else 'Facultyemeritus'})")
    titles = 0

    def paper(authors):
        nonlocal titles
        for a in authors:
            lines.append(f"publication(T{titles},{a})")
        titles += 1

    for s in students:
        if rng.random() < 0.85:
            lines.append(f"inPhase({s},{'PostQuals' if rng.random() < 0.6 else 'PreQuals'})")
        if rng.random() < 0.8:
            advisor = rng.choice(profs)
            for _ in range(rng.randint(0, 3)):
                paper([s, advisor])
        if rng.random() < 0.3:
            paper([s, rng.choice(people)])
    for p in profs:
        for _ in range(rng.randint(1, 3)):
            paper([p])
    with open(mln_path, "w") as f:
        f.write(PROGRAM)
    with open(db_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
