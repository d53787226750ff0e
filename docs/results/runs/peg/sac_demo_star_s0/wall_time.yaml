seconds: 3811
how: sum of the gaps between train.log's lines, each cut to three progress periods
