"""The benchmark tasks: phases, success rules, quality functions, strategies, score sheets."""
