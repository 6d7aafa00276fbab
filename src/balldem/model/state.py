"""The state a model holds, as components that own their arrays:
:class:`~balldem.model.discs.DiscArrays`, :class:`~balldem.model.contacts.ContactLists`
and :class:`~balldem.model.walls.WallTable`; the boundary controllers and the
materials are the model's other components."""

from __future__ import annotations

from dataclasses import dataclass, field

from balldem.model.contacts import ContactLists
from balldem.model.discs import DiscArrays
from balldem.model.walls import WallTable


@dataclass
class State:
    discs: DiscArrays = field(default_factory=DiscArrays)
    contacts: ContactLists = field(default_factory=ContactLists)
    walls: WallTable = field(default_factory=WallTable)

    def permute(self, perm, controllers):
        """Move the discs to new slots (new slot -> old slot ``perm``) and re-index
        everything that refers to slots."""
        inv = self.discs.permute(perm)
        self.contacts.permute(inv, self.discs.n)
        for c in controllers:
            c.permute(inv)
