a: { logical: { Edit b: {} } }
