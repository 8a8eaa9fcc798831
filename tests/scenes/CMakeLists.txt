# scene tests are added here
