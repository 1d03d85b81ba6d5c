"""The maths: collapsed predictives, features, the Rao-Blackwellised particle filter and the
leave-one-out predictives over particles and candidates."""
