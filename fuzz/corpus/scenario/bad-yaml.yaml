sim: {dt_s: [1, 2
  - :
	"unterminated
