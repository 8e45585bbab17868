// Placeholder: implemented by the formats work.
