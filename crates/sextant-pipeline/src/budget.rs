//! Error budgets and design calculators as result tables.
