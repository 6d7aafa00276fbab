"""``balldem bench``: the engine benchmark (see benchmarks/bench_engine.py)."""

from __future__ import annotations


def register(sub):
    p = sub.add_parser("bench", help="engine benchmark: disc-steps per second")
    p.add_argument("--sizes", type=int, nargs="+", default=[1_000, 10_000, 100_000, 1_000_000],
                   help="numbers of discs (default 1000 10000 100000 1000000)")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts to time (default 1 2)")
    p.add_argument("--json", help="also write the results to this JSON file")
    p.add_argument("--shuffle", action="store_true", help="create the discs in random order (as AUTO would)")
    p.set_defaults(func=run)


def run(args):
    from balldem.experiments.benchmark import main

    argv = ["--sizes", *map(str, args.sizes), "--threads", *map(str, args.threads)]
    if args.json:
        argv += ["--json", args.json]
    if args.shuffle:
        argv.append("--shuffle")
    main(argv)
    return 0
