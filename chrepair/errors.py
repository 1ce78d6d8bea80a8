"""Exception types raised by chrepair."""


class MeshError(ValueError):
    """A mesh file or mesh array is unusable.

    The message always names the source (a file path, or ``"<array>"`` for
    in-memory data) and the problem, e.g.
    ``"cow.obj: mesh has no faces"``.

    Attributes
    ----------
    source : str
        The file path or ``"<array>"``.
    problem : str
        What is wrong with it.
    """

    def __init__(self, source, problem):
        self.source = str(source)
        self.problem = str(problem)
        super().__init__(f"{self.source}: {self.problem}")
