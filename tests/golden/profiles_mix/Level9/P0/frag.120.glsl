#version 120

void main()
{
    gl_FragData[0] = vec4(0.25, 0.5, 1.0, 1.0);
}

