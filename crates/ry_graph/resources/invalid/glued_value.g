a: { size: [1 2]shape: box }
